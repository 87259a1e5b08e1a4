"""The processes of a robot: behaviour processes started through ROSLaunch (`spawner`,
`slow_process_monitor`), and what each process imports and logs (`lean`, `standin`,
`rosout`)."""
