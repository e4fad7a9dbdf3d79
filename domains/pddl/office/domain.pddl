; Office mail delivery for a robot whose actions are executed by biasing behaviors
; (plan-as-advice). Rooms open on one corridor through one door each. STRIPS with typing,
; one negative precondition (go-in-rm: the door is not blocked) and one universal effect
; (go-to-door). The mail-delivery mission (examples/mail_delivery) runs on this domain.
;   in-corridor        the robot is in the corridor
;   close-to ?r        the robot is in the corridor, close to the door of room ?r
;   at ?d              the robot is at door ?d (from localization; implies close-to)
;   in-room ?r         the robot is inside room ?r
;   door-of ?d ?r      door ?d leads to room ?r (static)
;   letter-at ?l ?r    letter ?l lies in room ?r
;   carrying ?l        the robot carries letter ?l
;   destination ?l ?r  letter ?l is addressed to room ?r (static)
;   delivered ?l       letter ?l has been handed over in its destination room
;   blocked ?d         door ?d cannot be passed (closed, obstructed); believed when go-in-rm
;                      failed at it (the executor's failure belief Blocked(?d))
(define (domain office)
  (:requirements :strips :typing :negative-preconditions :conditional-effects)
  (:types room door letter)
  (:predicates
    (in-corridor)
    (close-to ?r - room)
    (at ?d - door)
    (in-room ?r - room)
    (door-of ?d - door ?r - room)
    (letter-at ?l - letter ?r - room)
    (carrying ?l - letter)
    (destination ?l - letter ?r - room)
    (delivered ?l - letter)
    (blocked ?d - door))

  ; Move along the corridor to the door of room ?r. The robot is close to one door at a
  ; time: the move forgets the door it left, so that no plan interleaves go-to-door steps
  ; for different rooms. (Plain STRIPS cannot say this with the target as the only
  ; parameter; planners without universal effects get it compiled away.)
  (:action go-to-door
    :parameters (?r - room)
    :precondition (in-corridor)
    :effect (and (forall (?o - room) (not (close-to ?o))) (close-to ?r)))

  ; Turn to door ?d of room ?r, pass it and enter the room. Naming the door lets a
  ; blocked door rule the action out.
  (:action go-in-rm
    :parameters (?r - room ?d - door)
    :precondition (and (close-to ?r) (in-corridor) (door-of ?d ?r) (not (blocked ?d)))
    :effect (and (in-room ?r) (not (in-corridor)) (not (close-to ?r))))

  ; Find the door of room ?r from inside and leave into the corridor.
  (:action leave-rm
    :parameters (?r - room)
    :precondition (in-room ?r)
    :effect (and (in-corridor) (close-to ?r) (not (in-room ?r))))

  (:action pick-up
    :parameters (?l - letter ?r - room)
    :precondition (and (in-room ?r) (letter-at ?l ?r))
    :effect (and (carrying ?l) (not (letter-at ?l ?r))))

  (:action deliver
    :parameters (?l - letter ?r - room)
    :precondition (and (in-room ?r) (carrying ?l) (destination ?l ?r))
    :effect (and (delivered ?l) (letter-at ?l ?r) (not (carrying ?l)))))
