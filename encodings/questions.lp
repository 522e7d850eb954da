% ============================================================================ questions (S10-S11)
% A branch ends at its first question: the tick K of the question is the last event of the
% branch (nothing is pushed after it). The plan then holds only the question action.
ask(K,R) :- askc(K,R).
ask(K,R) :- askp(K,R).
asked :- ask(_,_).
% the variable asked: the first unknown one read (S9)
qv(K,V) :- ask(K,R), qvar(R,V,K).
knows(K,Q,V) :- qv(K,V), believes(Q,V,known,K), not myself(Q).
% the agent asked: for an action, its first participant who knows, else the first agent in
% declaration order who knows
pknows(K,Q,I) :- askp(K,_), nca(K,G), qv(K,V), participant(G,Q,I), knows(K,Q,V).
haspk(K) :- pknows(K,_,_).
qagent(K,Q) :- pknows(K,Q,I), I = #min{ J : pknows(K,_,J) }.
qagent(K,Q) :- ask(K,_), not haspk(K), knows(K,Q,_), agent(Q,I), I = #min{ J : knows(K,Q2,_), agent(Q2,J) }.
% the question action (myself, Q, E, a): it must be mapped and its preconditions must hold
qaction(K,G) :- qagent(K,Q), qv(K,V), qact(Q,V,G).
:- ask(K,_), not qaction(K,_).
ctx(R,K) :- qaction(K,G), pre(G,R).
:- qaction(K,G), pre(G,R), not ctrue(R,K).
