% ============================================================================ beliefs and communication
% S15.2: before a non-communication action, for each participant P other than myself
% (parameter order) and each variable V its preconditions read (canonical order S9):
% P's value unknown -> information, known -> consistent, a different value -> contradiction
% (Table 1 of the paper). The first inconsistency gives one communication action.
incons(K,P,V,information) :- checkc(K,G), pre(G,R), participant(G,P,_), not myself(P), bm,
                             reads(R,V,K), believes(P,V,unknown,K).
incons(K,P,V,contradiction) :- checkc(K,G), pre(G,R), participant(G,P,_), not myself(P), bm,
                             reads(R,V,K), believes(P,V,X,K), holds(V,Y,K), X != Y, not special(X).
% two defined sets differ in a member
incons(K,P,V,contradiction) :- checkc(K,G), pre(G,R), participant(G,P,_), not myself(P), bm,
                             reads(R,V,K), V = var(E,A), hasattr(E,A,set), believes(P,V,elems,K),
                             holds(V,elems,K), bmember(P,V,X,K), not hmember(V,X,K).
incons(K,P,V,contradiction) :- checkc(K,G), pre(G,R), participant(G,P,_), not myself(P), bm,
                             reads(R,V,K), V = var(E,A), hasattr(E,A,set), believes(P,V,elems,K),
                             holds(V,elems,K), hmember(V,X,K), not bmember(P,V,X,K).
% the first one: participants first, then variables
irank(K,P,V,I*nvars+O) :- incons(K,P,V,_), checkc(K,G), participant(G,P,I), varord(V,O).
firstrank(K,N) :- checkc(K,_), N = #min{ Rk : irank(K,_,_,Rk) }, N < #sup.
firstinc(K,P,V,T) :- firstrank(K,N), irank(K,P,V,N), incons(K,P,V,T).
% information about an entity every attribute of which is unknown to P: T = NULL
notallunk(K,P,E) :- firstinc(K,P,var(E,_),information), hasattr(E,A,_), not believes(P,var(E,A),unknown,K).
commneed(K,information,P,E,null)      :- firstinc(K,P,var(E,_),information), not notallunk(K,P,E).
commneed(K,information,P,E,attr(A))   :- firstinc(K,P,var(E,A),information), notallunk(K,P,E).
commneed(K,contradiction,P,E,attr(A)) :- firstinc(K,P,var(E,A),contradiction).
commtick(K) :- commneed(K,_,_,_,_).
% the communication action (myself, P, E, T) of the mapped type, inserted at this tick, before
% the action; its preconditions must hold (decomposition.lp); its implicit effect
% E(P).T = E(myself).T and its own effects are its leaf effects (state.lp)
occurs(K,C) :- commneed(K,T,P,E,A), commact(T,P,E,A,C).
:- commneed(K,T,P,E,A), not commact(T,P,E,A,_).
