"""What the scripts run: `bite_check` (`check`), `bite_sim` (`sim`), `bite_port` (`port`),
`bite_create_pkg` (`scaffold`), and where bite's own files are (`ownfiles`, `procs`)."""
