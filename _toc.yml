# Pages are numbered, headings within a page are not. Parts I and II are one chapter each of
# the notes, with the notes' sections as pages, so that the automatic numbers are the notes'
# own: 1.1, 1.2 and 2.1 to 2.3, the numbers the proof ids use (2.2-p9-composition).
# `numbered` is set per part: with parts, Jupyter Book ignores a global `numbered`.
format: jb-book
root: book/intro
parts:
  - caption: Front matter
    numbered: false
    chapters:
      - file: book/conventions
  - caption: "Part I: Matrices"
    numbered: 2
    chapters:
      - file: book/part-matrices
        sections:
          - file: book/matrices
          - file: book/matrix-problems
  - caption: "Part II: Quaternions"
    numbered: 2
    chapters:
      - file: book/part-quaternions
        sections:
          - file: book/quaternion-basics
          - file: book/quaternion-properties
          - file: book/why-quaternions
  - caption: "Part III: Beyond the notes"
    numbered: 1
    chapters:
      - file: book/euler-angles
      - file: book/interpolation
      - file: book/exponential-map
      - file: book/angular-velocity
      - file: book/many-rotations
      - file: book/other-software
      - file: book/reflections-drift
      - file: book/errata
  # pages to look things up in, not chapters to read in order: unnumbered
  - caption: Reference
    numbered: false
    chapters:
      - file: book/proof-catalogue
      - file: book/reference
      - file: book/bibliography
