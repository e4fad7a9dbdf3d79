#program step(k, j).
% --- step k -> j: from the pieces of point k to the pieces of point j = k + 1 ------------
% One program part, its parameters the two point indices. The compiler instantiates it
% either once per step with numbers (k = 0, j = 1; k = 1, j = 2; ...: the program stays
% stratified and clingo computes its single model while grounding; for long logs) or once
% with the variables K, J (one set of rules for every step, which clingo's solver settles;
% fewer rules to ground, for the small windows of online recognition). The rules that
% relate point k to point j, and top (no step after a recognition point), have the literal
% step(C, k, j) (chronicles.lp): a check when k and j are numbers, their domain when they
% are variables.

% Within a class Y (the runs and edges points k and j share), piece [A, Z] of point k
% gives the latest p_k < z for z in [A+1, A'], A' the start of the class's next piece.
% (Not for a recognition point: it has no step after it.)
top(C, B, k, Y, M) :- piece(C, B, k, _, _, Y),
    M = #max { A : piece(C, B, k, A, _, Y) }, step(C, k, j).
next(C, B, k, A, A2) :- piece(C, B, k, A, _, Y), top(C, B, k, Y, M), A < M,
    A2 = #min { A3 : piece(C, B, k, A3, _, Y), A3 > A }.
range(C, B, k, A, A2, Y) :- next(C, B, k, A, A2), piece(C, B, k, A, _, Y).
range(C, B, k, A, inf, Y) :- top(C, B, k, Y, A).

% With gap(C, k, G) (p_j - p_k >= G; G = 1 is the strict order), the piece gives the
% latest p_k <= z - G for z in [A+G, A'+G-1]. That range met with the admissible
% intervals of point j in the class: a tracking part (p_k = z - G, for z <= Z+G) and a
% constant part (p_k = Z, the piece's last tick).
meet(C, B, j, A, Lo, Hi, Y2) :- range(C, B, k, A, H, Y), adm(C, B, j, S, E, Y, Y2),
    gap(C, k, G), Lo = (A+G+S+|A+G-S|)/2, Hi = (H+G-1+E-|H+G-1-E|)/2, Lo <= Hi,
    step(C, k, j).
track(C, B, j, Lo, (Hi+Z+G-|Hi-Z-G|)/2, Y, A) :- meet(C, B, j, A, Lo, Hi, Y),
    piece(C, B, k, A, Z, _), gap(C, k, G), Lo <= Z+G, step(C, k, j).
hold(C, B, j, (Lo+Z+G+1+|Lo-Z-G-1|)/2, Hi, Y, A) :- meet(C, B, j, A, Lo, Hi, Y),
    piece(C, B, k, A, Z, _), gap(C, k, G), Z+G+1 <= Hi, step(C, k, j).
cand(C, B, j, L, H, Y) :- track(C, B, j, L, H, Y, _).
cand(C, B, j, L, H, Y) :- hold(C, B, j, L, H, Y, _).
cform(C, B, j, L, P, D+G, V) :- track(C, B, j, L, _, _, A), form(C, B, k, A, P, D, V),
    gap(C, k, G), step(C, k, j).
cform(C, B, j, L, k, G, inf) :- track(C, B, j, L, _, _, _), gap(C, k, G), step(C, k, j).
cform(C, B, j, L, P, neg, (Z-D+V-|Z-D-V|)/2) :- hold(C, B, j, L, _, _, A),
    piece(C, B, k, A, Z, _), form(C, B, k, A, P, D, V), step(C, k, j).
cform(C, B, j, L, k, neg, Z) :- hold(C, B, j, L, _, _, A), piece(C, B, k, A, Z, _),
    step(C, k, j).

% Metric bounds on point j:  p_j - p_P <= D  <=>  D_P <= D and z <= V_P + D.
broken(C, B, j, L) :- cand(C, B, j, L, _, _), within(C, P, j, D),
    cform(C, B, j, L, P, DP, _), DP > D.
cut(C, B, j, L, U) :- cand(C, B, j, L, _, _),
    U = #min { inf, -1; V + D, P : within(C, P, j, D), cform(C, B, j, L, P, _, V) }.
piece(C, B, j, L, (H+U-|H-U|)/2, Y) :- cand(C, B, j, L, H, Y), cut(C, B, j, L, U), L <= U,
    not broken(C, B, j, L).
form(C, B, j, L, P, D, V) :- piece(C, B, j, L, _, _), cform(C, B, j, L, P, D, V).

% Point j as a recognition point.
rpiece(C, B, A, Z) :- piece(C, B, j, A, Z, _), last(C, j).
rform(C, B, A, P, D, V) :- form(C, B, j, A, P, D, V), last(C, j).
