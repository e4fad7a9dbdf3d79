% --- step @K -> @J: from the pieces of point @K to the pieces of point @J ---------------
% Within a class Y (the runs and edges points @K and @J share), piece [A, Z] of point @K
% gives the latest p_@K < z for z in [A+1, A'], A' the start of the class's next piece.
% (Not for a recognition point: its pieces all share one class.)
top@K(C, B, Y, M) :- piece@K(C, B, _, _, Y), last(C, N), @K < N,
    M = #max { A : piece@K(C, B, A, _, Y) }.
next@K(C, B, A, A2) :- piece@K(C, B, A, _, Y), top@K(C, B, Y, M), A < M,
    A2 = #min { A3 : piece@K(C, B, A3, _, Y), A3 > A }.
range@K(C, B, A, A2, Y) :- next@K(C, B, A, A2), piece@K(C, B, A, _, Y).
range@K(C, B, A, inf, Y) :- top@K(C, B, Y, A).

% That range met with the admissible intervals of point @J in the class: a tracking part
% (p_@K = z - 1, for z <= Z+1) and a constant part (p_@K = Z, the piece's last tick).
meet@J(C, B, A, Lo, Hi, Y2) :- range@K(C, B, A, H, Y), adm(C, B, @J, S, E, Y, Y2),
    Lo = (A+1+S+|A+1-S|)/2, Hi = (H+E-|H-E|)/2, Lo <= Hi.
track@J(C, B, Lo, (Hi+Z+1-|Hi-Z-1|)/2, Y, A) :- meet@J(C, B, A, Lo, Hi, Y), piece@K(C, B, A, Z, _),
    Lo <= Z+1.
hold@J(C, B, (Lo+Z+2+|Lo-Z-2|)/2, Hi, Y, A) :- meet@J(C, B, A, Lo, Hi, Y), piece@K(C, B, A, Z, _),
    Z+2 <= Hi.
cand@J(C, B, L, H, Y) :- track@J(C, B, L, H, Y, _).
cand@J(C, B, L, H, Y) :- hold@J(C, B, L, H, Y, _).
cform@J(C, B, L, P, D+1, V) :- track@J(C, B, L, _, _, A), form@K(C, B, A, P, D, V).
cform@J(C, B, L, @K, 1, inf) :- track@J(C, B, L, _, _, _).
cform@J(C, B, L, P, neg, (Z-D+V-|Z-D-V|)/2) :- hold@J(C, B, L, _, _, A), piece@K(C, B, A, Z, _),
    form@K(C, B, A, P, D, V).
cform@J(C, B, L, @K, neg, Z) :- hold@J(C, B, L, _, _, A), piece@K(C, B, A, Z, _).

% Metric bounds on point @J:  p_@J - p_P <= D  <=>  D_P <= D and z <= V_P + D.
broken@J(C, B, L) :- cand@J(C, B, L, _, _), within(C, P, @J, D), cform@J(C, B, L, P, DP, _), DP > D.
cut@J(C, B, L, U) :- cand@J(C, B, L, _, _),
    U = #min { inf, -1; V + D, P : within(C, P, @J, D), cform@J(C, B, L, P, _, V) }.
piece@J(C, B, L, (H+U-|H-U|)/2, Y) :- cand@J(C, B, L, H, Y), cut@J(C, B, L, U), L <= U,
    not broken@J(C, B, L).
form@J(C, B, L, P, D, V) :- piece@J(C, B, L, _, _), cform@J(C, B, L, P, D, V).

% Point @J as a recognition point.
rpiece(C, B, A, Z) :- piece@J(C, B, A, Z, _), last(C, @J).
rform(C, B, A, P, D, V) :- form@J(C, B, A, P, D, V), last(C, @J).
