"""bite.engine.answerbook alone, without a plan: each contradiction named once whichever way
round it is met, repeated heartbeats no news, and a heartbeat's list of answers."""
from bite.engine.answerbook import RECENT, AnswerBook
from bite.team.answers import Answer

TEAM = ("w1", "w2", "w3")


def pick(barrier, ident, team):
    return Answer(barrier, ident, "pick", team, TEAM)


def test_a_contradiction_met_after_deciding_is_named_once():
    book = AnswerBook("w1", limit=16)
    mine = pick("expand:a", "e1", TEAM)
    assert book.decided(mine) == []
    theirs = pick("expand:a", "e2", ("w2",))           # w2 went alone: w1 put it along
    said = (theirs.format(),)
    assert book.heard("w2", said) == [(mine, "w2", theirs)]
    assert book.heard("w2", said) == [], "a repeated heartbeat is no news"
    assert book.heard("w2", said + (pick("expand:b", "e3", ("w2",)).format(),)) == [], \
        "named once, even when the heartbeat changed"


def test_a_contradiction_heard_before_deciding_is_named_when_deciding():
    book = AnswerBook("w1", limit=16)
    theirs = pick("expand:a", "e2", TEAM)               # w3 put w1 in a team w1 will not join
    assert book.heard("w3", (theirs.format(),)) == []
    mine = pick("expand:a", "e1", ("w1",))
    assert book.decided(mine) == [(mine, "w3", theirs)]


def test_agreeing_and_split_answers_are_no_contradiction():
    book = AnswerBook("w1", limit=16)
    book.decided(pick("expand:a", "e1", ("w1", "w2")))
    book.decided(pick("expand:b", "e4", ("w1",)))
    assert book.heard("w2", (pick("expand:a", "e1", ("w1", "w2")).format(),)) == []
    assert book.heard("w3", (pick("expand:b", "e5", ("w3",)).format(),)) == [], \
        "apart, neither team names the other"
    other_question = Answer("expand:a", "e9", "pick", ("w2",), ("w1", "w2"))
    assert book.heard("w2", (other_question.format(),)) == [], "asked about another team"


def test_a_heartbeat_tells_the_answers_behind_the_stack_then_the_last_ones():
    book = AnswerBook("w1", limit=64)
    answers = [pick(f"expand:{i}", f"e{i}", TEAM) for i in range(10)]
    for answer in answers:
        book.decided(answer)
    told = book.recent(["expand:1", "expand:gone"])
    assert told[0] == answers[1].format()
    assert list(told[1:]) == [a.format() for a in reversed(answers[-RECENT:])]
    small = AnswerBook("w1", limit=3)
    for answer in answers:
        small.decided(answer)
    assert small.mine("expand:0") is None and small.mine("expand:9") == answers[9]
