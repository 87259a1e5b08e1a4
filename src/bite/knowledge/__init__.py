"""One robot's knowledge: facts, versions and FUSE (`facts`), the knowledge base that
receives, fuses and informs (`base`), and what it is fed by its robot and team (`feed`,
`stackfeed`, `receipts`)."""
