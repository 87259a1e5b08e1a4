"""The recorded simulation stories (test/unit/stories.py) are told again line for line."""
import pytest

from stories import CASES, recorded, story


@pytest.mark.parametrize("name", sorted(CASES))
def test_the_story_is_told_as_recorded(name):
    now, before = story(name), recorded(name)
    assert now.splitlines() == before.splitlines(), \
        f"the story of {name} changed: python3 test/unit/stories.py --diff {name}"
