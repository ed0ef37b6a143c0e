# populated as the preprocess module gets code
