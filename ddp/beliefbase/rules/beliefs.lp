% The belief-update policy, independent of any domain.
%
% Python supplies, for every atom F of the vocabulary:
%   atom(F).                 F can be talked about
%   believed(F)  (external)  F is currently believed (accepted or asserted)
%   candidate(F) (external)  F is the new evidence decided in this solve (at most one)
% A domain's rules file supplies (in terms of atom/1, candidate/1, believed/1, prior/1,
% never holds/1 except in infer/2 bodies, so that the program stays stratified):
%   exclusive(F, G)    F and G cannot hold together (either way round); the newer evidence
%                      wins: a candidate F retracts a believed G, a candidate G a believed F
%   group(F, K)        the facts of group K are mutually exclusive (grounds linearly, unlike
%                      the pairs of exclusive/2); newer evidence wins as for exclusive/2
%   conflict(F, G, R)  the candidate F cannot be accepted because of G (a believed atom, or
%                      any term naming the obstacle); F is rejected for reason R. The rule
%                      states its own conditions on candidate/1 and prior/1.
%   infer(H, P)        H holds because of the premises P (an atom or a tuple of atoms);
%                      may use holds/1 in its body
% and may add integrity constraints (":- ..."): a candidate that makes the program
% unsatisfiable is rejected.

#external believed(F) : atom(F).
#external candidate(F) : atom(F).

% what the candidate would override, and what it must be consistent with
overridden(G) :- candidate(F), believed(G), exclusive(F, G), F != G.
overridden(G) :- candidate(F), believed(G), exclusive(G, F), F != G.
candidate_group(K) :- candidate(F), group(F, K).
overridden(G) :- candidate_group(K), group(G, K), believed(G), not candidate(G).
prior(G)      :- believed(G), not overridden(G).

rejected(F, G, R) :- candidate(F), conflict(F, G, R).
rejected(F)       :- rejected(F, _, _).
accepted(F)    :- candidate(F), not rejected(F).
some_accepted  :- accepted(_).
displaced(G)   :- overridden(G), some_accepted.

holds(F) :- believed(F), not displaced(F).
holds(F) :- accepted(F).
holds(H) :- infer(H, _).

% believed facts that cannot hold together (only a replayed log or a seed that breaks the
% rules gets here; the policy above never believes both): clash(F, G) for a believed F
% and G exclusive with it, clash(F, group(K)) for each believed member of a crowded group
clash(F, G) :- believed(F), believed(G), exclusive(F, G), F != G.
group_key(K) :- group(_, K).
crowded(K)  :- group_key(K), #count { F : believed(F), group(F, K) } > 1.
clash(F, group(K)) :- crowded(K), believed(F), group(F, K).

#show accepted/1.
#show rejected/3.
#show displaced/1.
#show infer/2.
#show clash/2.
