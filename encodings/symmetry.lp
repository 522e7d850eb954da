% ============================================================================ symmetry
% Interchangeable objects (translator/frontend/symmetry.py: every permutation of a class maps the
% problem to itself). Of the plans that rename each other, the one kept names the objects of
% a class in declaration order: a task naming an object is put on the list only once the
% object before it in its class has been named by a task on the list, or by an earlier
% binding of the same decomposition (the translator decides that case: no bneed fact).
% bneed(Q,O): SELECT candidate Q gives a subtask an object whose predecessor O must be named
% before; tobj(G,O): ground task G names predecessor O. Without classes no fact is emitted
% and nothing here is ground.

#program base.
gated(Q) :- bneed(Q,O).
used(1,O) :- ltask(1,B,G), tobj(G,O).

#program step(k).
% used(k,O): a task on the list before tick k names O, or did at an earlier tick (the atoms
% of tick k+1 are defined here, where ltask(k+1,_,_) is: each atom in one step only).
% The height is a named variable, not `_`: gringo projects an anonymous one out of ltask/3
% first, one rule per list entry even where no tobj fact joins (and auxiliary atoms carried
% from step to step): Rover p04, no classes, 40 ticks: 286 k ground rules, 199 k without.
used(k+1,O) :- ltask(k+1,B,G), tobj(G,O).
used(k+1,O) :- used(k,O).
% a gated candidate (one predecessor: it binds one object) is evaluated only once its
% predecessor is named; decomposition.lp evaluates the others
reach(k,Q) :- pass(k,P), bsel(P,Q,R), bneed(Q,O), used(k,O).
