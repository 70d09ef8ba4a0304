# Entailment 20: owl:inverseOf read both ways (OWL 2 RL prp-inv1 and prp-inv2 state the rule for
# p owl:inverseOf q in each direction), computed once when the ontology is loaded.
#
# p owl:inverseOf q gives q owl:inverseOf p in the entailed graph, so that the per-attempt inverse
# rule (queries/rules/30_inverse_properties.ru) is one lookup from the new triple's predicate.
PREFIX owl:    <http://www.w3.org/2002/07/owl#>
PREFIX afford: <https://w3id.org/afford/graph/>

INSERT { GRAPH afford:next { ?q owl:inverseOf ?p } }
WHERE {
  GRAPH afford:delta { ?p owl:inverseOf ?q }
}
