-- Fixture: tries to catch the instruction-limit error and carry on.
while true do
  pcall(function() while true do end end)
end
