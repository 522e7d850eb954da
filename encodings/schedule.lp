% ============================================================================ schedule (S19-S21)
% Causal links, precedence, begin and end times, each agent's stream, and the penalties of
% wastedTime and intricateLinks. Ground in two programs (fact sched):
% - the planner's, only when a wastedTime or intricateLinks rule needs the schedule;
% - the plan's: after the search, the chosen model's events, reads and writes as facts with
%   this file alone and the fact oneplan, ground once (translator/asp/solve/decode.py), which
%   reads the plan's links, times and streams from its atoms (part plan(k), below).
% Keys: s(V) myself's state variable V, b(Ag,V) agent Ag's belief of V.
#program step(k).
% the variables the action reads: those show.lp reports, and those the translator found
% static (sread), which only the schedule needs
stepread(k,V) :- occurs(k,G), sread(G,V), sched.
rd(k,s(V))    :- sched, stepread(k,V).
rd(k,b(Ag,V)) :- sched, stepbread(k,Ag,V).
wr(k,s(V))    :- sched, written(k,M,V), myself(M).
wr(k,b(Ag,V)) :- sched, written(k,Ag,V), not myself(Ag).
part(k,P)     :- sched, occurs(k,G), participant(G,P,I).
% lw(X,I,k): the last writer of X before tick k is the action at tick I (only for
% intricateLinks, fact needlinks: the fluent is ground per key, writer and tick), kept only
% up to the last tick L at which X can be read (rdlast/2, from the translator's rdend/2)
lw(X,k,k+1) :- needlinks, wr(k,X), rdlast(X,L), k < L.
lw(X,I,k+1) :- lw(X,I,k), not wr(k,X), rdlast(X,L), k < L.
% a causal link I -> k: k reads X, whose last writer is I (causal/3: the link's variables)
causal(I,k,X) :- rd(k,X), lw(X,I,k).
link(I,k) :- causal(I,k,X).
% precedence (S20): a causal link, a shared participant, or k writes what I read or wrote.
% For the times, any earlier writer of what k reads may stand for the last one: it precedes
% the last writer (both write the variable), so the latest end is the same.
prec(I,k) :- rd(k,X), wr(I,X), I < k.
prec(I,k) :- part(k,P), part(I,P), I < k.
prec(I,k) :- wr(k,X), rd(I,X), I < k.
prec(I,k) :- wr(k,X), wr(I,X), I < k.
% times (S21) as thresholds for the search (the plan's program: part plan(k), below), in the
% translator's time quantum (tdur/2): begge(k,T) "tick k's action begins at T or later",
% endge(k,T) "ends at T or later" (T >= 1). Begin is the latest end of a predecessor;
% end = begin + hi duration. (A #max aggregate here would be ground
% once per possible value; thresholds are ground once per predecessor and value.)
% lasts(k,D): the tick's action lasts D quanta. The ends are derived from it rather than from
% occurs/2, whose actions at a tick are many and whose durations few (clean-table: two): from
% occurs/2 every threshold would be ground once per action that can be at the tick (88 k
% of the 8-tape clean-table's 720 k ground rules).
lasts(k,D) :- sched, occurs(k,G), tdur(G,D).
begge(k,T) :- prec(I,k), endge(I,T).
endge(k,T) :- lasts(k,D), T = 1..D, not oneplan.
endge(k,T+D) :- begge(k,T), lasts(k,D).
actorof(k,A) :- sched, occurs(k,G), actor(G,A).
actorof(k,none) :- sched, occurs(k,G), not hasactor(G).
% first action of an agent's stream; seen(A,k): A took part in an action before tick k
firstp(A,k) :- part(k,A), not seen(A,k).
seen(A,k+1) :- part(k,A).
seen(A,k+1) :- seen(A,k).

% The penalties (S22), as terms penalty(N,W,Pri,T,k) of rule N: weight W at priority Pri
% for the term T, derived at tick k (penalties.lp minimizes them; decode.py sums each rule's).
% intricateLinks: each causal link between actions of different actors
penalty(N,W,Pri,(I,k),k) :- intricate(N,W,Pri), link(I,k), actorof(I,A1), actorof(k,A2), A1 != A2.
% wastedTime: end of the last - begin of the first - the durations of the stream, as a sum
% of terms; the end of the last is known once the horizon is (hpenalty/5, below)
penalty(N,-W,Pri,(A,first,T),k) :- wasted(N,A,W,Pri), firstp(A,k), begge(k,T).
penalty(N,-W*D,Pri,(A,k),k) :- wasted(N,A,W,Pri), part(k,A), lasts(k,D).

#program base.
hasactor(G) :- actor(G,A).
% the last tick at which a key can be read: myself's variable V, or agent Ag's belief of it
rdlast(s(V),L)    :- rdend(V,L).
rdlast(b(Ag,V),L) :- rdend(V,L), agent(Ag,I), not myself(Ag).

#program horizon(h).
% the stream's last action within the horizon (monotone: a later action only adds idle time,
% so this is a lower bound in the truncated solve as well: hz(h) is on in both modes)
#external hz(h).
partafter(A,K,h) :- hz(h), part(K,A), part(K2,A), K2 > K.
lastp(A,K,h) :- hz(h), part(K,A), not partafter(A,K,h).
% hpenalty(N,W,Pri,T,h): a penalty term of the horizon h (as penalty/5 of a tick)
hpenalty(N,W,Pri,(A,last,T),h) :- wasted(N,A,W,Pri), lastp(A,K,h), endge(K,T).

#program plan(k).
% The plan's times (S21), in the schedule program of one plan only (fact oneplan): there every
% time is known, so each begin is the latest end of a predecessor and each end the begin plus
% the duration, as the thresholds above say of every plan. The thresholds are not ground there
% (oneplan): once per quantum of each end and per predecessor, they would be most of the work
% of a long plan (40 actions of 999 and 1000 quanta: minutes, against 0.02 s along the ticks).
% latest(k,I,E): the latest end of a predecessor of k at a tick before I (0 if none)
latest(k,1,0) :- lasts(k,D).
latest(k,I+1,E) :- latest(k,I,E), I < k, not prec(I,k).
latest(k,I+1,E) :- latest(k,I,E), I < k, prec(I,k), ends(I,F), F <= E.
latest(k,I+1,F) :- latest(k,I,E), I < k, prec(I,k), ends(I,F), F > E.
begins(k,B) :- latest(k,k,B).
ends(k,B+D) :- begins(k,B), lasts(k,D).
