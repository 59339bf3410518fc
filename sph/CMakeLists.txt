# sph: see README
