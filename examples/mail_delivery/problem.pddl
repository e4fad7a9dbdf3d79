; The robot is in the corridor with letter1 for roomb. letter2 (in roomb, for roomc)
; only matters when a new goal Delivered(letter2) arrives during the run.
(define (problem mail-delivery)
  (:domain office-mission)
  (:objects
    rooma roomb roomc - room
    doora doorb doorc - door
    letter1 letter2 - letter)
  (:init
    (in-corridor)
    (door-of doora rooma) (door-of doorb roomb) (door-of doorc roomc)
    (carrying letter1) (destination letter1 roomb)
    (letter-at letter2 roomb) (destination letter2 roomc))
  (:goal (delivered letter1)))
