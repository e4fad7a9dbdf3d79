; 2 rooms on one corridor, letters to deliver: 1.
(define (problem office-2)
  (:domain office)
  (:objects
    rooma roomb - room
    doora doorb - door
    letter1 - letter)
  (:init
    (in-corridor) (door-of doora rooma) (door-of doorb roomb) (letter-at letter1 rooma)
    (destination letter1 roomb))
  (:goal (and
    (delivered letter1))))
