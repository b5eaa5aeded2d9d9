"""Chapter 10: transfer learning (model, experience, both) and scalability to Cases 5-7."""
