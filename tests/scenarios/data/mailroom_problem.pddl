; The robot starts in the mail room (rooma), where letter1 for roomb lies: pick it up,
; leave the room, go to roomb and deliver it.
(define (problem mail-delivery-mailroom)
  (:domain office-mission)
  (:objects
    rooma roomb roomc - room
    doora doorb doorc - door
    letter1 - letter)
  (:init
    (in-room rooma)
    (door-of doora rooma) (door-of doorb roomb) (door-of doorc roomc)
    (letter-at letter1 rooma) (destination letter1 roomb))
  (:goal (delivered letter1)))
