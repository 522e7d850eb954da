% ============================================================================ social rules (S22)
% Each rule at its own priority (weights in the objective unit, S23).
#program step(k).
% undesirableState: each state after an action in which the condition holds (no question)
ctx(R,k) :- act(k-1), ustate(N,R,P,Pri).
uhit(N,k-1) :- act(k-1), ustate(N,R,P,Pri), ctrue(R,k).

% undesirableSequence: the pattern on consecutive actions of the sequential plan, skipping
% communication actions unless the pattern names one. lastvis(N,k,K): the last visible action
% before tick k is at K; seqnext(N,K,k): the one at k follows the one at K. The seqmatch/2
% rules (first tick, last tick) are generated per pattern by the translator: the
% pattern's variables must bind consistently across its steps.
seqvis(N,k) :- useq(N,P,Pri,all), act(k).
seqvis(N,k) :- useq(N,P,Pri,plain), occurs(k,G), not comm(G,_).
lastvis(N,k+1,k) :- seqvis(N,k).
lastvis(N,k+1,K) :- lastvis(N,k,K), useq(N,P,Pri,Kind), not seqvis(N,k).
seqnext(N,K,k) :- seqvis(N,k), lastvis(N,k,K).
% the action at tick k matches step I of pattern N, with the values V of the variables
% other steps share (seqstep/4: the translator's match of each step on the ground tasks)
seqat(N,I,k,V) :- occurs(k,G), seqstep(N,I,G,V).
penalty(N,P,Pri,k,k) :- uhit(N,k-1), ustate(N,R,P,Pri).
penalty(N,P,Pri,K,k) :- seqmatch(N,K,k), useq(N,P,Pri,Kind).

#program horizon(h).
% effortBalancing: weight * |effort(A) - effort(B)|, effort = the costs of the actions whose
% actor the agent is; ge/4 fixes the sign, so the weak constraints sum the absolute value.
% It is not monotone in the plan's length: cur(h) is on for the horizon h being solved and
% off in the truncated solve of the optimality proof (where 0 is its lower bound).
#external cur(h).
ge(N,A,B,h) :- cur(h), effort(N,A,B,W,Pri),
             #sum{ C,K : occurs(K,G), actor(G,A), rawcost(G,C) ; -C,K : occurs(K,G), actor(G,B), rawcost(G,C) } >= 0.
lt(N,A,B,h) :- cur(h), effort(N,A,B,W,Pri), not ge(N,A,B,h).
hpenalty(N,W*C,Pri,(A,B,K),h)  :- ge(N,A,B,h), effort(N,A,B,W,Pri), occurs(K,G), actor(G,A), rawcost(G,C).
hpenalty(N,-W*C,Pri,(A,B,K),h) :- ge(N,A,B,h), effort(N,A,B,W,Pri), occurs(K,G), actor(G,B), rawcost(G,C).
hpenalty(N,W*C,Pri,(A,B,K),h)  :- lt(N,A,B,h), effort(N,A,B,W,Pri), occurs(K,G), actor(G,B), rawcost(G,C).
hpenalty(N,-W*C,Pri,(A,B,K),h) :- lt(N,A,B,h), effort(N,A,B,W,Pri), occurs(K,G), actor(G,A), rawcost(G,C).
