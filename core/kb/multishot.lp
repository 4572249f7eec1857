% Multi-shot interface: grounded once per domain, then each query assigns these externals.
#external use_defaults.
#external obs(in(O,R),I) : obj(O), room(R), step(I).
