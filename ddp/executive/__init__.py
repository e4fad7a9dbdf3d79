"""The executive: plans run as advice (paper Sec. 5).

Files follow the data flow: ``operators`` (a plan step as belief-base atoms) →
``executor`` (the current operator from the beliefs: done, skip, replan) →
``deliberation`` (one loop hook: localization and recognition into the belief base,
belief changes into the executor, the operator's influence column into the engine);
``localization`` and ``domain`` are the small protocols a domain package fills in;
``plot`` draws the operators over an activation plot.
"""
