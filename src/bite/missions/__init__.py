"""Generated missions: random plans, behaviours and methods (`generate`, `strategies`), run
on simulated robots (`simulate`) and checked against a reference interpreter of the
algorithm (`reference`)."""
