% Belief-base rules of the office domain (with ddp/beliefbase/rules/beliefs.lp).
% Atoms are the PDDL predicates in ASP spelling, objects as strings:
%   in_room("rooma"), in_corridor, at("doora"), close_to("rooma"),
%   door_of("doora", "rooma"), letter_at("letter1", "rooma"), carrying("letter1"),
%   delivered("letter1"); the unparameterized in_room comes from the Fig. 3 chronicle.

% The robot is in one place: entering a room ends being in any other room or in the
% corridor, and entering the corridor ends being in a room (newer evidence wins).
group(in_room(R), place) :- atom(in_room(R)).
group(in_room, place)    :- atom(in_room).
group(in_corridor, place) :- atom(in_corridor).

% The robot is at one door at a time.
group(at(D), door) :- atom(at(D)).

% A letter is in one place: in a room or carried; delivering it ends carrying it.
group(letter_at(L, R), letter(L)) :- atom(letter_at(L, R)).
group(carrying(L), letter(L))     :- atom(carrying(L)).
exclusive(delivered(L), carrying(L)) :- atom(delivered(L)), atom(carrying(L)).

% At(d) => CloseTo(r) for the room r that door d leads to (the paper's At(x) => CloseTo(x)).
infer(close_to(R), (at(D), door_of(D, R))) :- holds(at(D)), holds(door_of(D, R)).

% Being in room r is not believed while localization places the robot at another room's door.
% (Written with at_door_of/1 so that it grounds linearly in the number of rooms.)
at_door_of(S) :- prior(at(D)), prior(door_of(D, S)).
at_a_door     :- at_door_of(_).
conflict(in_room(R), at_another_door, "localization places the robot at another room's door") :-
    candidate(in_room(R)), at_a_door, not at_door_of(R).
