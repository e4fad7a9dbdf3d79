% Chronicle matching over segments: a forward sweep point by point (docs/asp-encoding.md).
%
% From the compiled chronicle (generated rules, see `ddp compile`):
%   bind(C, B)        binding B of the chronicle's variables (u when it has none)
%   adm(C, B, K, I)   point K may sit in segment I (every unary condition on K holds there)
%   same(C, K, I)     segments I and I+1 are in the same class for the pair (K, K+1): every
%                     run or edge span the gestalts make K and K+1 share is the same
%   last(C, N)        index of the recognition point
%   within(C, J, K, D)  bound  p_K - p_J <= D ticks
%
% The set of feasible assignments is closed under pointwise max, so for each tick z of
% point K there is a latest prefix M(z) = (p_0..p_K) ending at z. The sweep keeps *pieces*:
% maximal tick intervals [A, Z] of point K, inside one segment, on which every earlier
% point J of M(z) has the form  M(z)_J = min(z - D_J, C_J)  (form(C,B,K,A,J,D_J,C_J)).
% Tracking forms follow z; constant forms (D_J = neg) do not. Everything is stratified:
% clingo computes the one model while grounding, linear in the number of segments.

#const inf = 1000000000.
#const neg = -1000000000.

% Level 0: every admissible segment is a piece.
piece(C, B, 0, A, Z, I) :- bind(C, B), adm(C, B, 0, I), seg(I, A, Z).

% --- from the pieces of point K to the candidates of point K+1 --------------------------
% Piece [A, Z] of point K provides the latest p_K < z for z in [A+1, A'], A' the next
% piece's start in the same class (or the class's end).
later(C, B, K, A) :- piece(C, B, K, A, _, I), piece(C, B, K, A2, _, I), A2 > A.
next_in(C, B, K, A, A2) :- later(C, B, K, A), piece(C, B, K, A, _, I),
    A2 = #min { A3 : piece(C, B, K, A3, _, I), A3 > A }.
first_in(C, B, K, I, F) :- piece(C, B, K, _, _, I), F = #min { A : piece(C, B, K, A, _, I) }.

% zr(C, B, K, A, I, Lo, Hi): the part of piece A's range in segment I.
zr(C, B, K, A, I, A+1, A2) :- next_in(C, B, K, A, A2), piece(C, B, K, A, _, I), last(C, N), K < N.
zr(C, B, K, A, I, A+1, H) :- piece(C, B, K, A, _, I), not later(C, B, K, A), seg(I, _, H), A < H,
    last(C, N), K < N.
walk(C, B, K, A, I+1) :- piece(C, B, K, A, _, I), not later(C, B, K, A), same(C, K, I), last(C, N), K < N.
zr(C, B, K, A, I, L, F) :- walk(C, B, K, A, I), first_in(C, B, K, I, F), seg(I, L, _).
zr(C, B, K, A, I, L, H) :- walk(C, B, K, A, I), not first_in(C, B, K, I, _), seg(I, L, H).
walk(C, B, K, A, I+1) :- walk(C, B, K, A, I), not first_in(C, B, K, I, _), same(C, K, I).

% Candidates of point K+1 where it is admissible: a tracking part [L, min(H, Z+1)] where
% p_K = z - 1, and a constant part [max(L, Z+2), H] where p_K = Z, the piece's last tick.
track(C, B, K+1, L, H, J, K, A) :- zr(C, B, K, A, J, L, H), adm(C, B, K+1, J),
    piece(C, B, K, A, Z, _), H <= Z+1.
track(C, B, K+1, L, Z+1, J, K, A) :- zr(C, B, K, A, J, L, H), adm(C, B, K+1, J),
    piece(C, B, K, A, Z, _), L <= Z+1, H > Z+1.
hold(C, B, K+1, L, H, J, K, A) :- zr(C, B, K, A, J, L, H), adm(C, B, K+1, J),
    piece(C, B, K, A, Z, _), L >= Z+2.
hold(C, B, K+1, Z+2, H, J, K, A) :- zr(C, B, K, A, J, L, H), adm(C, B, K+1, J),
    piece(C, B, K, A, Z, _), L < Z+2, Z+2 <= H.

cand(C, B, K, L, H, J) :- track(C, B, K, L, H, J, _, _).
cand(C, B, K, L, H, J) :- hold(C, B, K, L, H, J, _, _).
cform(C, B, K+1, L, J, D+1, V) :- track(C, B, K+1, L, _, _, K, A), form(C, B, K, A, J, D, V).
cform(C, B, K+1, L, K, 1, inf) :- track(C, B, K+1, L, _, _, K, A).
cform(C, B, K+1, L, J, neg, Z-D) :- hold(C, B, K+1, L, _, _, K, A), piece(C, B, K, A, Z, _),
    form(C, B, K, A, J, D, V), Z-D <= V.
cform(C, B, K+1, L, J, neg, V) :- hold(C, B, K+1, L, _, _, K, A), piece(C, B, K, A, Z, _),
    form(C, B, K, A, J, D, V), Z-D > V.
cform(C, B, K+1, L, K, neg, Z) :- hold(C, B, K+1, L, _, _, K, A), piece(C, B, K, A, Z, _).

% --- metric bounds: p_K - p_J <= D  <=>  D_J <= D and z <= C_J + D -------------------
broken(C, B, K, L) :- cand(C, B, K, L, _, _), within(C, J, K, D), cform(C, B, K, L, J, DJ, _), DJ > D.
cut(C, B, K, L, Z) :- cand(C, B, K, L, H, _),
    Z = #min { H; V + D, J : within(C, J, K, D), cform(C, B, K, L, J, _, V) }.
piece(C, B, K, L, Z, I) :- cand(C, B, K, L, _, I), cut(C, B, K, L, Z), L <= Z, not broken(C, B, K, L).
form(C, B, K, L, J, D, V) :- piece(C, B, K, L, _, _), cform(C, B, K, L, J, D, V).

% --- occurrences: maximal runs of recognition ticks, dated by their first tick ----------
ends_at(C, B, Z+1) :- last(C, N), piece(C, B, N, _, Z, _).
occurrence(C, B, A) :- last(C, N), piece(C, B, N, A, _, _), not ends_at(C, B, A).
% The witness is the latest assignment with p_N = A; the fact's tick is its fact point.
witness(C, B, A, N, A) :- occurrence(C, B, A), last(C, N).
witness(C, B, A, J, A-D) :- occurrence(C, B, A), last(C, N), form(C, B, N, A, J, D, V), A-D <= V.
witness(C, B, A, J, V) :- occurrence(C, B, A), last(C, N), form(C, B, N, A, J, D, V), A-D > V.

#show occurrence/3.
#show witness/5.
