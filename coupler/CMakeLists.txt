# coupler: see README
