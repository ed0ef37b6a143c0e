# populated as the cache module gets code
