; 20 rooms on one corridor, letters to deliver: 4.
(define (problem office-20)
  (:domain office)
  (:objects
    rooma roomb roomc roomd roome roomf roomg roomh roomi roomj
    roomk rooml roomm roomn roomo roomp roomq roomr rooms roomt - room
    doora doorb doorc doord doore doorf doorg doorh doori doorj
    doork doorl doorm doorn dooro doorp doorq doorr doors doort - door
    letter1 letter2 letter3 letter4 - letter)
  (:init
    (in-corridor) (door-of doora rooma) (door-of doorb roomb) (door-of doorc roomc)
    (door-of doord roomd) (door-of doore roome) (door-of doorf roomf) (door-of doorg roomg)
    (door-of doorh roomh) (door-of doori roomi) (door-of doorj roomj) (door-of doork roomk)
    (door-of doorl rooml) (door-of doorm roomm) (door-of doorn roomn) (door-of dooro roomo)
    (door-of doorp roomp) (door-of doorq roomq) (door-of doorr roomr) (door-of doors rooms)
    (door-of doort roomt) (letter-at letter1 roomq) (destination letter1 roomm) (letter-at letter2 roomg)
    (destination letter2 roomf) (letter-at letter3 rooma) (destination letter3 roomb) (letter-at letter4 roomp)
    (destination letter4 roomm))
  (:goal (and
    (delivered letter1) (delivered letter2) (delivered letter3) (delivered letter4))))
