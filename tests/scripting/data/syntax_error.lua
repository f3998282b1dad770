-- Fixture: a syntax error on line 5 (a missing comma between two fields).
return {
  extends = "../../../procedures/scenarios/koreasat_i2",
  name = "syntax_error"
  duration = "1d",
}
