# fe: see README
