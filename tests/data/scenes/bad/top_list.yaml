# the top level is a sequence, not a map
- robot
- goal
