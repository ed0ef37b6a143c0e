# populated as the planner module gets code
