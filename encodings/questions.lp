% ============================================================================ questions (S10-S11)
% A branch ends at its first question: the tick of the question is the last event of the
% branch (nothing is pushed after it). The plan then holds only the question action.
#program step(k).
% an IF inside the effects of a non-communication action is evaluated by myself when it is
% executed (S10, S16): in walk order, the first active IF that reads a variable myself does not
% know asks (or, when nobody knows it, the branch has no plan); the action is then not executed
qctx(R,k)  :- execok(k,G), ifcond(G,J,R).
ctx(R,k)   :- execok(k,G), ifguard(G,J,R,Pol).
ifoff(k,J) :- execok(k,G), ifguard(G,J,R,pos), not ctrue(R,k).
ifoff(k,J) :- execok(k,G), ifguard(G,J,R,neg), ctrue(R,k).
ifunk(k,J) :- execok(k,G), ifcond(G,J,R), not ifoff(k,J), hasunk(R,k).
ifasks(k)  :- ifunk(k,J).
firstif(k,R) :- ifasks(k), J = #min{ J2 : ifunk(k,J2) }, execok(k,G), ifcond(G,J,R).
:- firstif(k,R), blocked(R,k).
askif(k,R) :- firstif(k,R), not blocked(R,k).

ask(k,R) :- askc(k,R).
ask(k,R) :- askp(k,R).
ask(k,R) :- askif(k,R).
% the variable asked: the first unknown one read (S9)
qv(k,V) :- ask(k,R), qvar(R,V,k).
knows(k,Q,V) :- qv(k,V), believes(Q,V,known,k), not myself(Q).
% the agent asked: for an action, its first participant who knows, else the first agent in
% declaration order who knows
actask(k) :- askp(k,R).
actask(k) :- askif(k,R).
pknows(k,Q,I) :- actask(k), nca(k,G), qv(k,V), participant(G,Q,I), knows(k,Q,V).
haspk(k) :- pknows(k,Q,V).
qagent(k,Q) :- pknows(k,Q,I), I = #min{ J : pknows(k,_,J) }.
qagent(k,Q) :- ask(k,R), not haspk(k), knows(k,Q,V), agent(Q,I), I = #min{ J : knows(k,Q2,_), agent(Q2,J) }.
% the question action (myself, Q, E, a): it must be mapped and its preconditions must hold
qaction(k,G) :- qagent(k,Q), qv(k,V), qact(Q,V,G).
qok(k) :- qaction(k,G).
:- ask(k,R), not qok(k).
ctx(R,k) :- qaction(k,G), pre(G,R).
:- qaction(k,G), pre(G,R), not ctrue(R,k).
% the reason of the question (docs/output.md, "reason"): the agent asked and the variable;
% myself's value is unknown and the agent's known. The task whose condition reads it (a
% method's goal, preconditions or binding filter, an action's preconditions or an IF of its
% effects) is the front of the list at tick k, front/2.
reason(k,question,Q,V) :- qagent(k,Q), qv(k,V).
