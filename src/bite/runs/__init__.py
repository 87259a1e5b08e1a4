"""A recorded run: read back from its bag (`bagtrace`), checked (`story`), drawn as one page
(`report`) and shown as the team at a glance (`monitor`)."""
