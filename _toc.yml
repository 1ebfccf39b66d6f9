# Table of contents: one page per thesis chapter, then the book's own pages. jupyter-book fails on
# entries whose file does not exist, so a chapter is added here when its file is committed.
format: jb-book
root: book/intro
chapters:
  - file: book/ch2_background
    sections:
      - file: book/ch2b_newton_euler
      - file: book/ch2c_armstrong
  - file: book/ch2_exercises
  - file: book/ch3_kinematics
  - file: book/ch3_exercises
  - file: book/ch4_dynamics
  - file: book/ch4_exercises
  - file: book/ch5_designer
  - file: book/ch5_exercises
  - file: book/ch6_summary
  - file: book/ch6_exercises
  - file: book/beyond
    sections:
      - file: book/beyond_physical
      - file: book/beyond_control
  - file: book/reproduction_report
  - file: book/appendix_validation
  - file: book/teachers
  - file: book/glossary
  - file: book/bibliography
