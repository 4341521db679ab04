"""Tools of the CPG biped: harness, search, recorder, report, inspection."""
