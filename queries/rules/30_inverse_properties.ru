# Rule 30: inverse properties on assertions.
#
# Paper, Section III: "every property has an appropriately named inverse property".
# OWL 2 RL prp-inv1 and prp-inv2: p owl:inverseOf q, x p y  gives  y q x (and the other way). The
# entailed graph states each inverseOf both ways (queries/entailment/20), so one form covers both.
PREFIX owl:    <http://www.w3.org/2002/07/owl#>
PREFIX afford: <https://w3id.org/afford/graph/>

INSERT { GRAPH afford:next { ?y ?inverse ?x } }
WHERE {
  GRAPH afford:delta { ?x ?property ?y }
  ?property owl:inverseOf ?inverse .
  FILTER(isIRI(?y))
}
