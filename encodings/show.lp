% ============================================================================ interface
% What translator/asp/solve/decode.py reads back: the events of each tick, the question, the
% reason of each communication action (translator/asp/reasons.py), the reads and writes of
% each action (the facts of the plan's schedule program, schedule.lp), and the social rules'
% penalty terms. Reads the translator found static (sread) are derived by schedule.lp from
% the facts.
#program step(k).
stepread(k,V)     :- occurs(k,G), pre(G,R), reads(R,V,k).
stepread(k,V)     :- occurs(k,G), eguard(G,I,R,Pol), reads(R,V,k).
stepread(k,V)     :- occurs(k,G), eff(G,I,Op,N,Tgt,A,VN), reads(N,V,k).
stepread(k,V)     :- occurs(k,G), eff(G,I,Op,TB,Tgt,A,N), reads(N,V,k).
stepbread(k,Ag,V) :- occurs(k,G), pre(G,R), breads(R,Ag,V,k).
stepbread(k,Ag,V) :- occurs(k,G), eguard(G,I,R,Pol), breads(R,Ag,V,k).
stepbread(k,Ag,V) :- occurs(k,G), eff(G,I,Op,TB,Tgt,A,N), breads(N,Ag,V,k).
stepbread(k,P,V)  :- occurs(k,G), not comm(G,_), pre(G,R), reads(R,V,k), participant(G,P,I), not myself(P), bm.
% the grounding loop of solve.py stops when no task list is possible after tick k
alive(k+1) :- nonempty(k+1).
#program base.
#show occurs/2.
#show choose/2.
#show lin/3.
#show rlin/2.
#show skip/1.
#show ask/2.
#show qaction/2.
#show qagent/2.
#show qv/2.
#show uhit/2.
#show seqmatch/3.
#show stepread/2.
#show stepbread/3.
#show written/3.
#show leftwork/3.
#show front/2.
#show reason/4.
#show reasonval/3.
#show reasonmem/3.
#show penalty/5.
#show hpenalty/5.
