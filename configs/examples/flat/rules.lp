% A rule of our own, over the axioms' predicates (core/kb/rules.lp): tools are never in the
% bathroom. The simulated worlds obey it (a placement breaking it is drawn again), and with
% "exclusions": true the prior of a tool gives the bathroom no support.
-holds(in(X,bathroom),I) :- member(X,tool), step(I).
