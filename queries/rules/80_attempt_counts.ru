# Rule 80: the attempt counts, the evidence the policies weigh.
#
# Paper, Section III.A: every attempt is evidence for the action it tried. The writer writes an
# action class once per (object type, grasp, outcome) met, and marks each attempt in the delta
# alone (`?action g:newAttempt true`, never stored); this rule replaces the action's count
# (g:attemptCount, 0 when it has none yet) by the count plus one, in the attempt's transaction.
#
# Counts are not OWL entailments: they live in a graph of their own (afford:counts), the only
# graph a rule may DELETE from. The DL check and the comparison of the rules with a reasoner
# leave that graph out.
PREFIX g:      <https://w3id.org/afford/grasping#>
PREFIX afford: <https://w3id.org/afford/graph/>

DELETE { GRAPH afford:counts { ?action g:attemptCount ?old } }
INSERT { GRAPH afford:counts { ?action g:attemptCount ?new } }
WHERE {
  GRAPH afford:delta { ?action g:newAttempt true }
  OPTIONAL { GRAPH afford:counts { ?action g:attemptCount ?old } }
  BIND (COALESCE(?old, 0) + 1 AS ?new)
}
