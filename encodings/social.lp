% ============================================================================ social rules (S22)
% Penalties count only in complete plans; each rule at its own priority.

% undesirableState: each state after an action in which the condition holds (no question)
ctx(R,K+1) :- occurs(K,_), ustate(_,R,_,_).
uhit(N,K) :- occurs(K,_), ustate(N,R,_,_), ctrue(R,K+1).
:~ uhit(N,K), ustate(N,_,P,Pri), not asked. [P@Pri, N, K]

% undesirableSequence: the pattern on consecutive actions of the sequential plan, skipping
% communication actions unless the pattern names one. seqmatch/2 rules are generated per
% pattern by the translator (variables must bind consistently across the pattern's steps).
seqvis(N,K) :- useq(N,_,_,all), occurs(K,_).
seqvis(N,K) :- useq(N,_,_,plain), occurs(K,G), not comm(G,_).
seqnext(N,K1,K2) :- seqvis(N,K1), K2 = #min{ K3 : seqvis(N,K3), K3 > K1 }, seqvis(N,K2).
:~ seqmatch(N,K), useq(N,P,Pri,_), not asked. [P@Pri, N, K]

% effortBalancing: weight * |effort(A) - effort(B)|, effort = the costs of the actions whose
% actor the agent is; ge/3 fixes the sign, so the weak constraints sum the absolute value
ge(N,A,B) :- effort(N,A,B,_,_),
             #sum{ C,K : occurs(K,G), actor(G,A), rawcost(G,C) ; -C,K : occurs(K,G), actor(G,B), rawcost(G,C) } >= 0.
:~ effort(N,A,B,W,Pri), ge(N,A,B), occurs(K,G), actor(G,A), rawcost(G,C), not asked. [W*C@Pri, N, A, B, K]
:~ effort(N,A,B,W,Pri), ge(N,A,B), occurs(K,G), actor(G,B), rawcost(G,C), not asked. [-W*C@Pri, N, A, B, K]
:~ effort(N,A,B,W,Pri), not ge(N,A,B), occurs(K,G), actor(G,B), rawcost(G,C), not asked. [W*C@Pri, N, A, B, K]
:~ effort(N,A,B,W,Pri), not ge(N,A,B), occurs(K,G), actor(G,A), rawcost(G,C), not asked. [-W*C@Pri, N, A, B, K]
