% ============================================================================ beliefs and communication
% S15.2: before a non-communication action, for each participant P other than myself
% (parameter order) and each variable V its preconditions read (canonical order S9):
% P's value unknown -> information, known -> consistent, a different value -> contradiction
% (Table 1 of the paper). The first inconsistency gives one communication action.
#program step(k).
% gread(k,G,P,V): G's preconditions read V, P is a participant of G; cread drops the action
gread(k,G,P,V) :- checkc(k,G), pre(G,R), participant(G,P,I), not myself(P), bm, reads(R,V,k).
cread(k,P,V) :- gread(k,G,P,V).
incons(k,P,V,information)   :- cread(k,P,V), believes(P,V,unknown,k).
incons(k,P,V,contradiction) :- cread(k,P,V), believes(P,V,X,k), holds(V,Y,k), X != Y, not special(X).
% two defined sets differ in a member
incons(k,P,V,contradiction) :- cread(k,P,V), V = var(E,A), hasattr(E,A,set), believes(P,V,elems,k),
                               holds(V,elems,k), bmember(P,V,X,k), not hmember(V,X,k).
incons(k,P,V,contradiction) :- cread(k,P,V), V = var(E,A), hasattr(E,A,set), believes(P,V,elems,k),
                               holds(V,elems,k), hmember(V,X,k), not bmember(P,V,X,k).
% the first one: participants first, then variables
% (through gread, so one rule per read of each candidate action, not per pair of them)
irank(k,P,V,I*nvars+O) :- gread(k,G,P,V), incons(k,P,V,X), participant(G,P,I), varord(V,O).
anyinc(k) :- irank(k,P,V,Rk).
firstrank(k,N) :- anyinc(k), N = #min{ Rk : irank(k,_,_,Rk) }.
firstinc(k,P,V,T) :- firstrank(k,N), irank(k,P,V,N), incons(k,P,V,T).
% information about an entity every attribute of which is unknown to P: T = NULL
notallunk(k,P,E) :- firstinc(k,P,var(E,A2),information), hasattr(E,A,Kind), not believes(P,var(E,A),unknown,k).
commneed(k,information,P,E,null)      :- firstinc(k,P,var(E,A),information), not notallunk(k,P,E).
commneed(k,information,P,E,attr(A))   :- firstinc(k,P,var(E,A),information), notallunk(k,P,E).
commneed(k,contradiction,P,E,attr(A)) :- firstinc(k,P,var(E,A),contradiction).
commtick(k) :- anyinc(k).
% the communication action (myself, P, E, T) of the mapped type, at this tick, before the
% action; its preconditions must hold (decomposition.lp); its implicit effect
% E(P).T = E(myself).T and its own effects are its leaf effects (state.lp)
occurs(k,C) :- commneed(k,T,P,E,A), commact(T,P,E,A,C).
commok(k) :- commneed(k,T,P,E,A), commact(T,P,E,A,G).
:- commtick(k), not commok(k).
% the reason of the communication action of tick k (docs/output.md, "reason"), read back by
% translator/asp/reasons.py: reason(k,Case,P,V) the Table 1 case, the agent and the variable
% read first; reasonval(k,mine|theirs,X) myself's value and P's (for a contradiction), a
% set's members in reasonmem/3. The action whose preconditions read V is the front of the
% list at tick k, front/2 (shown: one atom per tick, where a rule pairing it with the
% variables would ground one atom per candidate action and read).
reason(k,T,P,V)       :- firstinc(k,P,V,T).
reasonval(k,mine,X)   :- firstinc(k,P,V,T), holds(V,X,k).
reasonval(k,theirs,X) :- firstinc(k,P,V,contradiction), believes(P,V,X,k).
reasonmem(k,mine,X)   :- firstinc(k,P,V,T), hmember(V,X,k).
reasonmem(k,theirs,X) :- firstinc(k,P,V,contradiction), bmember(P,V,X,k).
