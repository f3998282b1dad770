-- Fixture: os (like io, package, debug) does not exist in a scenario.
os.execute("true")
return {}
