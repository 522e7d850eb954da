% ============================================================================ social rules (S22)
% Penalties count only in complete plans; each rule at its own priority.
#program step(k).
% undesirableState: each state after an action in which the condition holds (no question)
ctx(R,k) :- act(k-1), ustate(_,R,_,_).
uhit(N,k-1) :- act(k-1), ustate(N,R,_,_), ctrue(R,k).

% undesirableSequence: the pattern on consecutive actions of the sequential plan, skipping
% communication actions unless the pattern names one. lastvis(N,k,K): the last visible action
% before tick k is at K; seqnext(N,K,k): the one at k follows the one at K. The seqmatch/2
% rules are generated per pattern by the translator (variables bind across the steps).
seqvis(N,k) :- useq(N,_,_,all), act(k).
seqvis(N,k) :- useq(N,_,_,plain), occurs(k,G), not comm(G,_).
lastvis(N,k+1,k) :- seqvis(N,k).
lastvis(N,k+1,K) :- lastvis(N,k,K), useq(N,_,_,_), not seqvis(N,k).
seqnext(N,K,k) :- seqvis(N,k), lastvis(N,k,K).

#program check(h).
:~ uhit(N,K), ustate(N,_,P,Pri), not asked. [P@Pri, N, K]
:~ seqmatch(N,K), useq(N,P,Pri,_), not asked. [P@Pri, N, K]

% effortBalancing: weight * |effort(A) - effort(B)|, effort = the costs of the actions whose
% actor the agent is; ge/3 fixes the sign, so the weak constraints sum the absolute value
ge(N,A,B) :- effort(N,A,B,_,_),
             #sum{ C,K : occurs(K,G), actor(G,A), rawcost(G,C) ; -C,K : occurs(K,G), actor(G,B), rawcost(G,C) } >= 0.
:~ effort(N,A,B,W,Pri), ge(N,A,B), occurs(K,G), actor(G,A), rawcost(G,C), not asked. [W*C@Pri, N, A, B, K]
:~ effort(N,A,B,W,Pri), ge(N,A,B), occurs(K,G), actor(G,B), rawcost(G,C), not asked. [-W*C@Pri, N, A, B, K]
:~ effort(N,A,B,W,Pri), not ge(N,A,B), occurs(K,G), actor(G,B), rawcost(G,C), not asked. [W*C@Pri, N, A, B, K]
:~ effort(N,A,B,W,Pri), not ge(N,A,B), occurs(K,G), actor(G,A), rawcost(G,C), not asked. [-W*C@Pri, N, A, B, K]
