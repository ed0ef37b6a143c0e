# populated as the tools module gets code
