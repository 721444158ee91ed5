# gait-steps term off: the fitness's factor for counted alternating steps,
# (let stepping (map (gait-steps foot.l foot.r) ...)), becomes 1, so a
# shuffler earns what a stepper of the same progress does.
s/(let stepping (map (gait-steps foot\.l foot\.r) [^)]*))/(let stepping 1)/
