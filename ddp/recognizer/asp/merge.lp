% For plain clingo only (`ddp compile`; ddp itself merges in Python, matching.py): the
% occurrences of a chronicle with alternatives from the union of its variants' pieces,
% and the inner chronicles' occurrences of `occurs NAME` as fact intervals (generated,
% after the chronicles' rules), so that clingo on `ddp compile`'s program and the facts of
% `ddp qa --asp` gives `ddp replay`'s answer.
%
% dated(C, P): point P dates the fact of chronicle C (with alternatives; generated).
#defined dated/2.

#program merge.
% vcover: the index buckets a variant's piece meets. A piece's first tick A starts an
% occurrence unless A - 1 lies in a piece of some variant (of the same binding).
vcover(C, B, X, A, Z) :- vpiece(C, _, B, A, Z), X = A/w..Z/w.
vcovered(C, B, A) :- vpiece(C, _, B, A, _), vcover(C, B, (A-1)/w, A2, Z2), A2 <= A-1, A-1 <= Z2.
occurrence(C, B, A) :- vpiece(C, _, B, A, _), not vcovered(C, B, A).
% Every variant with a piece starting at A has its latest assignment there (its forms at
% A): the fact tick is the largest of their fact points, the witness the latest
% assignment of the first variant (by number) reaching it.
vfact(C, B, A, I, (A-D+W-|A-D-W|)/2) :- occurrence(C, B, A), vpiece(C, I, B, A, _),
    dated(C, P), vform(C, I, B, A, P, D, W).
vfact(C, B, A, I, A) :- occurrence(C, B, A), vpiece(C, I, B, A, _), dated(C, P),
    variant(V, C, I), last(V, P).
vbest(C, B, A, T) :- vfact(C, B, A, _, _), T = #max { T2 : vfact(C, B, A, _, T2) }.
vwin(C, B, A, I) :- vbest(C, B, A, T), I = #min { I2 : vfact(C, B, A, I2, T) }.
witness(C, B, A, P, (A-D+W-|A-D-W|)/2) :- vwin(C, B, A, I), vform(C, I, B, A, P, D, W).
witness(C, B, A, N, A) :- vwin(C, B, A, I), variant(V, C, I), last(V, N).
