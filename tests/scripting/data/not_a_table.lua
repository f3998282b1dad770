-- Fixture: returns a number instead of the scenario table.
return 42
