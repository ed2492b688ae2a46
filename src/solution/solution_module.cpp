// module solution
