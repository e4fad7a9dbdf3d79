; The robot starts in the mail room, where letter1 for roomb lies: pick it up, leave the
; mail room, go along the corridor to roomb and deliver the letter.
(define (problem mail-delivery-mailroom)
  (:domain office)
  (:objects
    mailroom rooma roomb roomc - room
    doorm doora doorb doorc - door
    letter1 - letter)
  (:init
    (in-room mailroom)
    (door-of doorm mailroom) (door-of doora rooma) (door-of doorb roomb) (door-of doorc roomc)
    (letter-at letter1 mailroom) (destination letter1 roomb))
  (:goal (delivered letter1)))
