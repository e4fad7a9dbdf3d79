; The robot is in the corridor with two letters for roomb; the mission's goal is letter1
; delivered. letter2 only matters when a new goal Delivered(letter2) arrives during the
; run (the new_goal fault).
(define (problem mail-delivery)
  (:domain office)
  (:objects
    rooma roomb roomc - room
    doora doorb doorc - door
    letter1 letter2 - letter)
  (:init
    (in-corridor)
    (door-of doora rooma) (door-of doorb roomb) (door-of doorc roomc)
    (carrying letter1) (destination letter1 roomb)
    (carrying letter2) (destination letter2 roomb))
  (:goal (delivered letter1)))
