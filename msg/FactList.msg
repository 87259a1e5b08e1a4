# Fact versions passed between a robot's main node and its knowledge base.
Fact[] facts
