# symmetry off: the (symmetry (pair ...) ...) form goes (on biped-stride
# two lines, the second ending the form with "))"), so every joint angle
# has a controller of its own and the right side sees no shifted clock.
/^[[:space:]]*(symmetry[[:space:]]/,/))[[:space:]]*$/d
