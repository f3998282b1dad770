-- Fixture: a extends b extends a.
return { extends = "extends_cycle_a" }
