# servo off: every joint angle loses its (servo KP KD), so its controller's
# output is the joint's torque (clamped to its (torque T)), not a target
# angle for a PD controller.
s/ (servo [0-9.]* [0-9.]*)//g
