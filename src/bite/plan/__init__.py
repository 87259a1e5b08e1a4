"""The plan model: plan.xml and dependencies.xml read (`model`, with the safe reader `xmlread`),
their problems found, and the plan drawn (`dot`)."""
