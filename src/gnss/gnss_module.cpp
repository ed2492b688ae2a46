// module gnss
