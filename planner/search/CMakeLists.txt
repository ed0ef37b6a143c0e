# rsc::search: the primitives of one RSC node and one run's state, from which
# the planners are built; the blocking graph and the lazy removal planner
# (planByRemovals) on it.
rsc_library(search
  SOURCES search.cpp blocking_graph.cpp removal_planner.cpp
  PUBLIC rsc::motion rsc::plan rsc::cache)
