# A fact version for the behaviour processes of the listed entries (their onReceive).
string[] entries
Fact fact
