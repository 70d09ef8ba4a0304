# Rule 60: which actions each object type affords.
#
# Paper, Section III.A: "define newObject affords(newAction)". The writer states
# T subClassOf (affords some A); the rule indexes it as T g:affordsAction A, the link the
# policies follow from an object type to its actions and their outcomes.
PREFIX g:      <https://w3id.org/afford/grasping#>
PREFIX owl:    <http://www.w3.org/2002/07/owl#>
PREFIX rdfs:   <http://www.w3.org/2000/01/rdf-schema#>
PREFIX afford: <https://w3id.org/afford/graph/>

INSERT { GRAPH afford:next { ?type g:affordsAction ?action } }
WHERE {
  GRAPH afford:delta {
    ?type rdfs:subClassOf ?restriction .
    ?restriction owl:onProperty g:affords ; owl:someValuesFrom ?action .
  }
}
