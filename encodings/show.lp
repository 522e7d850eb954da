% ============================================================================ interface
% What solve.py reads back: the events of each tick, the question, and the reads and writes
% of each action (for causal links, precedence and the schedule, S19-S21).
stepread(K,V)     :- occurs(K,G), pre(G,R), reads(R,V,K).
stepread(K,V)     :- occurs(K,G), eguard(G,_,R,_), reads(R,V,K).
stepread(K,V)     :- occurs(K,G), eff(G,_,_,N,_,_,_), reads(N,V,K).
stepread(K,V)     :- occurs(K,G), eff(G,_,_,_,_,_,N), reads(N,V,K).
stepbread(K,Ag,V) :- occurs(K,G), pre(G,R), breads(R,Ag,V,K).
stepbread(K,Ag,V) :- occurs(K,G), eguard(G,_,R,_), breads(R,Ag,V,K).
stepbread(K,Ag,V) :- occurs(K,G), eff(G,_,_,_,_,_,N), breads(N,Ag,V,K).
stepbread(K,P,V)  :- occurs(K,G), not comm(G,_), pre(G,R), reads(R,V,K), participant(G,P,_), not myself(P), bm.
#show occurs/2.
#show choose/2.
#show skip/1.
#show rootlin/1.
#show ask/2.
#show qaction/2.
#show qagent/2.
#show qv/2.
#show uhit/2.
#show seqmatch/2.
#show stepread/2.
#show stepbread/3.
#show written/3.
