% aspomdp knowledge base: the domain-independent axioms of the paper's §III-A.
%
% The domain supplies facts (generated from the KB JSON by core/kb/knowledge_base.cpp):
%   room(R). class(C). subclass(C,P).   % C is a child of P in the class tree
%   obj(O). is(O,C).                    % O is an instance of (primary) class C
%   initially_on(O1,O2).                % O1 stands on O2 at step 1
%   default_class(D,C). default_room(D,R). weak_exception(D,E). strong_exception(D,E).
%   step(1..n).
% Observations arrive as obs(F,I): "fluent F was observed to hold at step I" (facts in the
% reference path, externals in the multi-shot path), and use_defaults switches the defaults.

% ---- Statics: class membership through the hierarchy ----
member(O,C) :- is(O,C).
member(O,P) :- member(O,C), subclass(C,P).
below(C,P) :- subclass(C,P).
below(C,A) :- below(C,P), subclass(P,A).
% O is known not to be of class E, unless E lies below O's given class (then O might be an E:
% an object known only as a "book" might be a cookbook).
maybe_member(O,E) :- is(O,C), below(E,C).
-member(O,E) :- obj(O), class(E), not member(O,E), not maybe_member(O,E).

% ---- Fluents ----
basic_fluent(in(O,R)) :- obj(O), room(R).
basic_fluent(on(O1,O2)) :- initially_on(O1,O2).
basic_fluent(accessible(R)) :- room(R).
defined_fluent(exists(C,R)) :- class(C), room(R).

holds(F,I) :- obs(F,I).
holds(on(O1,O2),1) :- initially_on(O1,O2).
% Rooms are accessible unless observed otherwise.
holds(accessible(R),1) :- room(R), not -holds(accessible(R),1).

% ---- Reasoning rules 1-3 of §III-A ----
% (1) an object of class C in room R means an instance of C exists in R;
holds(exists(C,R),I) :- holds(in(O,R),I), is(O,C).
% (2) existence propagates up the class hierarchy;
holds(exists(C1,R),I) :- holds(exists(C2,R),I), subclass(C2,C1).
% (3) an object is in one room only.
-holds(in(O,R2),I) :- holds(in(O,R1),I), room(R2), R1 != R2.
% An object standing on another is in the same room ("books are on the bookshelf"), both ways:
% where the book is seen, so is its shelf (else the shelf's default would contradict the sighting).
holds(in(O1,R),I) :- holds(on(O1,O2),I), holds(in(O2,R),I).
holds(in(O2,R),I) :- holds(on(O1,O2),I), holds(in(O1,R),I).

% ---- Closed world assumption for defined fluents ----
-holds(F,I) :- defined_fluent(F), step(I), not holds(F,I).

% ---- Inertia axioms for basic fluents ----
holds(F,I+1) :- basic_fluent(F), holds(F,I), step(I+1), not -holds(F,I+1).
-holds(F,I+1) :- basic_fluent(F), -holds(F,I), step(I+1), not holds(F,I+1).

% ---- Defaults: "members of class C are usually in room R" ----
% in(X,R) <- C(X), not ab(d(X)), not -in(X,R)    (§III-A)
% Defaults describe the initial situation (step 1) and inertia carries them forward. Applied
% at every step, a default would compete with inertia once an observation at step 1 has
% placed X elsewhere (two answer sets at step 2).
holds(in(X,R),1) :- use_defaults, default_class(D,C), default_room(D,R), member(X,C),
                    not ab(D,X), not -holds(in(X,R),1).
% An object standing on another takes its room from its support, never from a default of its own
% class: a pillow on the sofa is where the sofa is. (Else a stack whose members' defaults name
% different rooms would have one answer set per default.)
stacked(X) :- initially_on(X,_).
ab(D,X) :- default_class(D,_), stacked(X).
% Weak exception, both forms of the paper: the default does not apply to a known E, nor to a
% member of C that might be an E.
ab(D,X) :- weak_exception(D,E), member(X,E).
ab(D,X) :- weak_exception(D,E), default_class(D,C), member(X,C), not -member(X,E).
% Strong exception: members of E are not in the default's room. An observation of X in that
% room wins over it (the world is what the sensors say; the exception is only a belief).
-holds(in(X,R),1) :- use_defaults, strong_exception(D,E), default_room(D,R), member(X,E),
                     not located(X,R), not stacked(X).
located(X,R) :- obs(in(X,R),1).
located(X,R) :- initially_on(X,Y), located(Y,R).
located(Y,R) :- initially_on(X,Y), located(X,R).

#show holds/2.
#show -holds/2.
