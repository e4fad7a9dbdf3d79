% Qualitative activations as intervals, and which segment lies in which.
%
% Input facts (written by `ddp qa --asp`, one per run, edge or segment, never per tick):
%   seg(I, Lo, Hi)                 segment I = ticks Lo..Hi; segments 0, 1, 2, ... tile the
%                                  log; every run, edge and fact interval starts at a
%                                  segment start and ends at a segment end
%   hi(Ch, R, S, E)   lo(Ch, R, S, E)       valid H / L run R of channel Ch, ticks S..E
%   rise(Ch, R, SL, T1, T2, EH)    rising edge leaving L run R (ticks SL..T1) into the
%                                  H run T2..EH; fall(Ch, R, SH, T1, T2, EL) mirrored
%   fint(F, P, Args, S, E)         fact interval F: P(Args) holds over ticks S..E
%
% A point of a chronicle sits in a segment; what a segment lies in is all that matters.

% key(Ch, Kind, Id, I): segment I lies in H run Id (h), L run Id (l), in the span of rising
% edge Id (rs: from the start of its L run to the end of its H run) or of falling edge Id (fs).
% Each walks from the run's first segment forward: linear in the number of segments.
key(Ch, h, R, I) :- hi(Ch, R, S, _), seg(I, S, _).
key(Ch, h, R, I+1) :- key(Ch, h, R, I), hi(Ch, R, _, E), seg(I+1, A, _), A <= E.
key(Ch, l, R, I) :- lo(Ch, R, S, _), seg(I, S, _).
key(Ch, l, R, I+1) :- key(Ch, l, R, I), lo(Ch, R, _, E), seg(I+1, A, _), A <= E.
key(Ch, rs, R, I) :- rise(Ch, R, S, _, _, _), seg(I, S, _).
key(Ch, rs, R, I+1) :- key(Ch, rs, R, I), rise(Ch, R, _, _, _, E), seg(I+1, A, _), A <= E.
key(Ch, fs, R, I) :- fall(Ch, R, S, _, _, _), seg(I, S, _).
key(Ch, fs, R, I+1) :- key(Ch, fs, R, I), fall(Ch, R, _, _, _, E), seg(I+1, A, _), A <= E.

% The parts of an edge's span where a gestalt's endpoints go: rl / rh = the L run a rise
% leaves and the H run it reaches; fh / fl likewise for a fall.
part(Ch, rl, R, I) :- key(Ch, rs, R, I), rise(Ch, R, _, T1, _, _), seg(I, _, B), B <= T1.
part(Ch, rh, R, I) :- key(Ch, rs, R, I), rise(Ch, R, _, _, T2, _), seg(I, A, _), A >= T2.
part(Ch, fh, R, I) :- key(Ch, fs, R, I), fall(Ch, R, _, T1, _, _), seg(I, _, B), B <= T1.
part(Ch, fl, R, I) :- key(Ch, fs, R, I), fall(Ch, R, _, _, T2, _), seg(I, A, _), A >= T2.

% fin(P, Args, I): P(Args) holds over all of segment I.
finr(F, I) :- fint(F, _, _, S, _), seg(I, S, _).
finr(F, I+1) :- finr(F, I), fint(F, _, _, _, E), seg(I+1, A, _), A <= E.
fin(P, Args, I) :- finr(F, I), fint(F, P, Args, _, _).
