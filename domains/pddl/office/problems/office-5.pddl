; 5 rooms on one corridor, letters to deliver: 2.
(define (problem office-5)
  (:domain office)
  (:objects
    rooma roomb roomc roomd roome - room
    doora doorb doorc doord doore - door
    letter1 letter2 - letter)
  (:init
    (in-corridor) (door-of doora rooma) (door-of doorb roomb) (door-of doorc roomc)
    (door-of doord roomd) (door-of doore roome) (letter-at letter1 roomd) (destination letter1 roome)
    (letter-at letter2 roome) (destination letter2 roomb))
  (:goal (and
    (delivered letter1) (delivered letter2))))
