-- Fixture: the base scenario does not exist.
return { extends = "no_such_base" }
