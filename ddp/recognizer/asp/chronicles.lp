% Chronicle matching: a forward sweep over the points, on intervals (docs/asp-encoding.md).
%
% From the compiled chronicle (generated rules, see `ddp compile`):
%   bind(C, B)          binding B of the chronicle's variables (u when it has none)
%   adm(C, B, K, S, E, X, Y)   point K may lie anywhere in ticks S..E (the intersection of
%                       the intervals its gestalts ask for); X names the runs and edges it
%                       shares there with point K-1, Y those it shares with point K+1
%   last(C, N)          index of the recognition point
%   within(C, J, K, D)  bound  p_K - p_J <= D ticks
%   gap(C, K, G)        p_K+1 - p_K >= G ticks (1: the strict order; more: a lower bound)
%
% The set of feasible assignments is closed under pointwise max, so for each tick z of
% point K there is a latest feasible prefix M(z) = (p_0..p_K) with p_K = z. The sweep keeps
% *pieces*: intervals [A, Z] of point K's feasible ticks on which every earlier point P has
% the form  M(z)_P = min(z - D, V)   (form(C, B, K, A, P, D, V)): tracking when D is small,
% constant when D = neg. The step rules from point K to point K + 1 are the program part
% step(k, j) of step.lp.

#defined within/4. #defined gap/3. #defined variant/3. #defined form/7. #defined rpiece/4. #defined rform/6.

#const inf = 1000000000.
#const neg = -1000000000.

% The steps of each chronicle: from point K to point K + 1, up to its recognition point.
step(C, K, K+1) :- last(C, N), K = 0..N-1.

% Point 0: its admissible intervals are its pieces.
piece(C, B, 0, S, E, Y) :- adm(C, B, 0, S, E, _, Y).

% --- occurrences: maximal runs of recognition ticks, dated by their first tick ----------
% (rpiece / rform: the pieces and forms of each chronicle's recognition point.)
ends_at(C, B, Z+1) :- rpiece(C, B, _, Z).
occurrence(C, B, A) :- rpiece(C, B, A, _), not ends_at(C, B, A), not variant(C, _, _).
% The witness is the latest assignment with p_N = A; the fact's tick is its fact point.
witness(C, B, A, N, A) :- occurrence(C, B, A), last(C, N).
witness(C, B, A, P, (A-D+V-|A-D-V|)/2) :- occurrence(C, B, A), rform(C, B, A, P, D, V).

% --- alternatives (``or``): variant(V, C, I) says V is the I-th conjunctive variant of C.
% Each variant is swept on its own (a disjunction would break the closure under max); the
% union of their recognition ticks is not an interval join clingo does cheaply, so their
% pieces are shown and ddp merges them (matching.py): vpiece(C, I, B, A, Z) a piece
% [A, Z] of recognition ticks of variant I, vform(C, I, B, A, P, D, V) its forms.
vpiece(C, I, B, A, Z) :- rpiece(V, B, A, Z), variant(V, C, I).
vform(C, I, B, A, P, D, W) :- rform(V, B, A, P, D, W), variant(V, C, I).

#show occurrence/3.
#show witness/5.
#show vpiece/5.
#show vform/7.
