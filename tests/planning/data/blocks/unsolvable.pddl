; Two blocks cannot each stand on the other.
(define (problem blocks-cycle)
  (:domain blocks)
  (:objects a b)
  (:init (clear a) (clear b) (ontable a) (ontable b) (handempty))
  (:goal (and (on a b) (on b a))))
