; 50 rooms on one corridor, letters to deliver: 10.
(define (problem office-50)
  (:domain office)
  (:objects
    rooma roomb roomc roomd roome roomf roomg roomh roomi roomj
    roomk rooml roomm roomn roomo roomp roomq roomr rooms roomt
    roomu roomv roomw roomx roomy roomz roomaa roomab roomac roomad
    roomae roomaf roomag roomah roomai roomaj roomak roomal roomam rooman
    roomao roomap roomaq roomar roomas roomat roomau roomav roomaw roomax - room
    doora doorb doorc doord doore doorf doorg doorh doori doorj
    doork doorl doorm doorn dooro doorp doorq doorr doors doort
    dooru doorv doorw doorx doory doorz dooraa doorab doorac doorad
    doorae dooraf doorag doorah doorai dooraj doorak dooral dooram dooran
    doorao doorap dooraq doorar dooras doorat doorau doorav dooraw doorax - door
    letter1 letter2 letter3 letter4 letter5 letter6 letter7 letter8 letter9 letter10 - letter)
  (:init
    (in-corridor) (door-of doora rooma) (door-of doorb roomb) (door-of doorc roomc)
    (door-of doord roomd) (door-of doore roome) (door-of doorf roomf) (door-of doorg roomg)
    (door-of doorh roomh) (door-of doori roomi) (door-of doorj roomj) (door-of doork roomk)
    (door-of doorl rooml) (door-of doorm roomm) (door-of doorn roomn) (door-of dooro roomo)
    (door-of doorp roomp) (door-of doorq roomq) (door-of doorr roomr) (door-of doors rooms)
    (door-of doort roomt) (door-of dooru roomu) (door-of doorv roomv) (door-of doorw roomw)
    (door-of doorx roomx) (door-of doory roomy) (door-of doorz roomz) (door-of dooraa roomaa)
    (door-of doorab roomab) (door-of doorac roomac) (door-of doorad roomad) (door-of doorae roomae)
    (door-of dooraf roomaf) (door-of doorag roomag) (door-of doorah roomah) (door-of doorai roomai)
    (door-of dooraj roomaj) (door-of doorak roomak) (door-of dooral roomal) (door-of dooram roomam)
    (door-of dooran rooman) (door-of doorao roomao) (door-of doorap roomap) (door-of dooraq roomaq)
    (door-of doorar roomar) (door-of dooras roomas) (door-of doorat roomat) (door-of doorau roomau)
    (door-of doorav roomav) (door-of dooraw roomaw) (door-of doorax roomax) (letter-at letter1 roomap)
    (destination letter1 roomaf) (letter-at letter2 roomp) (destination letter2 roomn) (letter-at letter3 rooma)
    (destination letter3 roomd) (letter-at letter4 rooman) (destination letter4 roomag) (letter-at letter5 roomy)
    (destination letter5 roomae) (letter-at letter6 roomaj) (destination letter6 roomaf) (letter-at letter7 roomau)
    (destination letter7 roomab) (letter-at letter8 roomah) (destination letter8 rooman) (letter-at letter9 roomt)
    (destination letter9 roomaq) (letter-at letter10 roomb) (destination letter10 roomam))
  (:goal (and
    (delivered letter1) (delivered letter2) (delivered letter3) (delivered letter4)
    (delivered letter5) (delivered letter6) (delivered letter7) (delivered letter8)
    (delivered letter9) (delivered letter10))))
