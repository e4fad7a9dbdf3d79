% Qualitative activations as intervals of ticks, and a coarse index to intersect them.
%
% Input facts (written by `ddp qa --asp`: one per run, edge or fact, never one per tick):
%   ticks(N)                        the log has ticks 0..N-1
%   hi(Ch, R, S, E)  lo(Ch, R, S, E)        valid H / L run R of channel Ch: ticks S..E
%   rise(Ch, R, SL, T1, T2, EH)     rising edge leaving L run R (ticks SL..T1) for the
%                                   H run T2..EH;  fall(Ch, R, SH, T1, T2, EL) mirrored
%   fint(F, P, Args, S, E)          fact interval F: P(Args) holds over ticks S..E
%   #const w = ...                  bucket width (ticks) of the index below
%
% ivl(Family, Id, S, E): the intervals a chronicle point can be asked to lie in, one
% program part per family (named after it); a program has the parts its chronicles use.
%   h(Ch), l(Ch)      a valid H / L run (Id = run)
%   rs(Ch), fs(Ch)    the span of an edge: from the start of the run it leaves to the end
%                     of the run it reaches (Id = the run it leaves)
%   rl(Ch), rh(Ch)    the L run a rise leaves / the H run it reaches (Id as for rs)
%   fh(Ch), fl(Ch)    the H run a fall leaves / the L run it reaches
%   nh(Ch) … nf(Ch)   a gap of nohi … nofall (Id = the gap), for absences ``no K(S)``
%   fact(P, Args)     an interval where the fact holds
%   all               the whole log (a point with no condition)
%   nohi(Ch, G, S, E)  nolo(...)    gap G of channel Ch: ticks S..E hold no tick of a valid
%                                   H (L) run; norise(...) nofall(...): no rising (falling)
%                                   edge reaches its new level at a tick of S..E
#defined hi/4. #defined lo/4. #defined rise/6. #defined fall/6. #defined fint/5.
#defined nohi/4. #defined nolo/4. #defined norise/4. #defined nofall/4.

#program h.
ivl(h(Ch), R, S, E) :- hi(Ch, R, S, E).
#program l.
ivl(l(Ch), R, S, E) :- lo(Ch, R, S, E).
#program rs.
ivl(rs(Ch), R, S, E) :- rise(Ch, R, S, _, _, E).
#program rl.
ivl(rl(Ch), R, S, T1) :- rise(Ch, R, S, T1, _, _).
#program rh.
ivl(rh(Ch), R, T2, E) :- rise(Ch, R, _, _, T2, E).
#program fs.
ivl(fs(Ch), R, S, E) :- fall(Ch, R, S, _, _, E).
#program fh.
ivl(fh(Ch), R, S, T1) :- fall(Ch, R, S, T1, _, _).
#program fl.
ivl(fl(Ch), R, T2, E) :- fall(Ch, R, _, _, T2, E).
#program nh.
ivl(nh(Ch), G, S, E) :- nohi(Ch, G, S, E).
#program nl.
ivl(nl(Ch), G, S, E) :- nolo(Ch, G, S, E).
#program nr.
ivl(nr(Ch), G, S, E) :- norise(Ch, G, S, E).
#program nf.
ivl(nf(Ch), G, S, E) :- nofall(Ch, G, S, E).
#program fact.
ivl(fact(P, Args), F, S, E) :- fint(F, P, Args, S, E).
#program all.
ivl(all, 0, 0, N-1) :- ticks(N).

#program index.
% ivb(Family, Id, Bucket): the interval meets bucket Bucket = tick / w. Intervals that
% intersect share the bucket of the intersection's first tick, so joins of intervals go
% through a shared bucket (a few candidates each), never through all pairs. For long
% logs (offline); the small windows of online recognition join the intervals directly.
% The compiled chronicles say which families are joined so: indexed(Family) and, for
% the intervals of a fact P, indexed_fact(P).
#defined indexed/1. #defined indexed_fact/1.
ivb(X, R, S/w..E/w) :- ivl(X, R, S, E), indexed(X).
indexed(fact(P, Args)) :- fint(_, P, Args, _, _), indexed_fact(P).
