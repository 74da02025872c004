arms: [1, 2
object: {type: elastic
