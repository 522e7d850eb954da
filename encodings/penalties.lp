% ============================================================================ penalties (S22)
% The social rules' penalties in the objective. Each rule derives its terms as atoms:
% penalty(N,W,Pri,T,k) at tick k and hpenalty(N,W,Pri,T,h) for the horizon h (schedule.lp:
% wastedTime, intricateLinks; social.lp: undesirableState, undesirableSequence,
% effortBalancing): weight W (in the objective unit, S23) at priority Pri for the term T of
% rule N. A term counts once, whatever the tick or horizon that derives it, as a weak
% constraint's tuple does. The atoms are shown, so the plan's penalty per rule is the sum of
% its terms' weights (translator/asp/solve/decode.py).
#program step(k).
:~ penalty(N,W,Pri,T,k). [W@Pri, N, T]

#program horizon(h).
:~ hpenalty(N,W,Pri,T,h). [W@Pri, N, T]
